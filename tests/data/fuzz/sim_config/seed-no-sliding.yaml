# Habitat's allow_sliding: false. A move that meets a wall stops at the
# contact instead of sliding the rest along it (Monaci et al., 3DV 2026:
# sliding opens shortcuts that inflate image-goal navigation results).
sliding: false
