# Demo programs; see README.md.
