	sample: false
torch_threads: 1
