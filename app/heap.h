// Heap settings of the command-line program, made before any large
// allocation (main's first step).
#ifndef NULLSPACE_APP_HEAP_H_
#define NULLSPACE_APP_HEAP_H_

namespace nullspace {

// Keeps large freed blocks in the heap for reuse and backs the heap with
// transparent huge pages where the kernel allows them (madvise mode).
//
// Why: every first touch of a fresh 4 KiB page is a fault, and in a
// virtual machine a costly one (about 8 µs on the CI machines, measured).
// The fits allocate and free many P×P matrices (4 MB at 700 weights) and
// read whole files into memory; with `method: policy`, N = 10⁵, 700
// weights, faults were ~15 % of the process. A 2 MiB page takes one fault
// where 4 KiB pages take 512.
void ConfigureHeap();

}  // namespace nullspace

#endif  // NULLSPACE_APP_HEAP_H_
