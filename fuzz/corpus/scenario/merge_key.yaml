base: &b {k: 1}
x:
  <<: *b
