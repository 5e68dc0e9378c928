"""Golden files: broken nets (``NAME.yaml``) and the exact messages they give (``NAME.expected``).

Refresh the expected files after a deliberate change of wording with
``.venv/bin/python -m tests.net.golden.update`` and review the diff before committing.
"""
