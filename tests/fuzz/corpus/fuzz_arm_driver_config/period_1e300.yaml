arm: {period_us: 1e300, buses: [{name: a}], motors: [{bus: a, command_id: 1, reply_id: 2, model: DM4310}]}
