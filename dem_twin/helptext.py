"""Help text for the commands."""


def first_paragraph(doc: str) -> str:
    """A docstring's first paragraph on one line: a command's ``argparse`` description
    (its first line alone stops mid-sentence where the paragraph wraps)."""
    return " ".join(doc.strip().split("\n\n")[0].split())
