# Controller and SDK tests.
