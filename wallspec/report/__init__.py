"""`wallspec report`: every verification stage in one place, as markdown, HTML, JUnit and JSON."""
