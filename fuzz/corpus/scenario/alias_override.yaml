#set b.k=2
#set a.list.1=7
defaults: &d {k: 1, list: [1, 2]}
a: *d
b: *d
