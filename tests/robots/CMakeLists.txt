# Robot-model tests (conformance).
