# Host tests.
