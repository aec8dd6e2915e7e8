"""What the checks of tests/output share: requirements collected as they fail, each printed at once."""
import sys


class Requirements:
    def __init__(self, check_name):
        self.check_name = check_name
        self.failures = []

    def require(self, condition, message):
        if not condition:
            self.failures.append(message)
            print("%s: FAIL: %s" % (self.check_name, message))

    def exit_if_failed(self, summary):
        """Exit 1, printing how many failed and @p summary, when any requirement failed."""
        if self.failures:
            print("%s: %d %s" % (self.check_name, len(self.failures), summary))
            sys.exit(1)
