"""`wallspec tune`: search for a better rule base among proved candidates only."""
