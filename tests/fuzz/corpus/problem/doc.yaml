%YAML 1.2
---
data: "x.csv"
method: potential
...
