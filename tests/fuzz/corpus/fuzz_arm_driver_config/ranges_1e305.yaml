arm: {buses: [{name: a}], motors: [{bus: a, command_id: 1, reply_id: 2, ranges: {p_max_rad: 1e305}}]}
