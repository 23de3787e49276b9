pose_noise: {drift: 1}
sliding: [1]
