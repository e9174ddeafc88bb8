a:
  b: &m
    c: *m
