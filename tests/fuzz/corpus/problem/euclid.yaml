data: d.csv
method: euclid
tolerance: 1e-9
reconstructed: r.csv
