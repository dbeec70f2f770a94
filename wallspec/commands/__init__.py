"""One module per ``wallspec`` command; ``common`` holds what they share. ``wallspec.cli``
registers them."""
