data: &a x.csv
method: *a
