"""``python -m thermovib``: the command-line interface."""
from thermovib.cli import run

run()
