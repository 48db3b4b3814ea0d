data: x.csv
method: potential
model:
  width: 0
