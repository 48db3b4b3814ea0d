data: [1, 2]
method: policy
