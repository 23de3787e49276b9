switch_threshold: 0.7
ghost_validity: depth
