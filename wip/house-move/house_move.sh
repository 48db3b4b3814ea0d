#!/usr/bin/env bash
# Issue 16's folder moves and include rewrite; see house_move.py. Run at the
# top of a clean nullspace worktree:  bash wip/house-move/house_move.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
python3 "$here/house_move.py"
# Include blocks re-sorted after the rewrite, in the files it changed only.
git diff --name-only -M HEAD -- '*.cc' '*.h' | xargs -r clang-format -i
git add -A
git diff --cached --name-only --diff-filter=AR HEAD -- '*.cc' '*.h' |
  xargs -r clang-format -i
git add -A
git status --short | wc -l | xargs echo "files changed (staged, not committed):"
