torch_threads: 2
