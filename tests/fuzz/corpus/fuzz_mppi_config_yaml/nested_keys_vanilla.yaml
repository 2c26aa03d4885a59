scoring: vanilla
weights: {collision: 500}
cat: {p_max_collision: 0.3}
