{data: a.csv, method: integrate, integration: euler, model: {centres: 10, width: auto}}
