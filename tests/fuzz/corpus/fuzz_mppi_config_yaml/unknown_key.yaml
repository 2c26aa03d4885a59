{samples: 64, horizont: 10}
