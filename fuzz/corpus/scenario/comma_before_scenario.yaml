,
sim: 1
