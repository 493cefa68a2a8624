"""``python -m thermovib``: the command-line interface."""

from thermovib.cli import run

if __name__ == "__main__":
    run()
