# expect-key: (none)
# why: a file with nothing but comments holds no scene.
