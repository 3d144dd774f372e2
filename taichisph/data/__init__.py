"""Published measurements the tests and tools/validate.py compare with (README.md here lists them)."""
