"""The exceptions of coba (raised by the extension with the CLI's messages)."""


class ParseError(ValueError):
    """A file or text that could not be read as an instance or allocation.

    ``str(error)`` is the message ``coba`` prints; ``source`` names the input,
    ``line`` is 1-based (0: none), ``pointer`` the JSON pointer ("" if none),
    ``reason`` the message without its place.
    """

    def __init__(self, message, source="", line=0, pointer="", reason=""):
        super().__init__(message)
        self.source = source
        self.line = line
        self.pointer = pointer
        self.reason = reason


ParseError.__module__ = "coba"


class InvalidInstance(ValueError):
    """A well-formed instance that means nothing; ``problems`` lists every
    problem (each with ``.pointer`` and ``.message``)."""

    def __init__(self, problems):
        self.problems = list(problems)
        count = len(self.problems)
        head = f"instance is not meaningful: {count} problem{'' if count == 1 else 's'}"
        super().__init__("; ".join([head] + [p.describe() for p in self.problems]))


InvalidInstance.__module__ = "coba"


class NoAllocation(Exception):
    """Raised by a Python allocator under test (gap_study, coba.testing) to say
    it found no allocation; ``str(error)`` is the reason ("candidate-absent",
    "robot-conflict", "temporal", or any word of yours). Returning None says
    the same with the reason "none"."""


NoAllocation.__module__ = "coba"


class InvalidConfig(ValueError):
    """A simulation config (coba.sim) whose values are out of range.

    ``problems`` lists every problem (``.pointer``, a JSON pointer into the
    config format, and ``.message``); ``source`` names the config ("<dict>",
    "the default config" or a file). ``str(error)`` is what ``coba sim``
    prints for it, a line per problem, without the ``coba sim: `` prefix.
    """

    def __init__(self, source, problems, context=""):
        self.source = source
        self.problems = list(problems)
        super().__init__("\n".join(f"{source}: {context}at {p.describe()}" for p in self.problems))


InvalidConfig.__module__ = "coba"
