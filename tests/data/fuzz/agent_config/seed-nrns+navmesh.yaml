torch_threads: 1
