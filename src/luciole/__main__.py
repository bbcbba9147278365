"""``python -m luciole``: the same as the ``luciole`` command."""

from luciole.cli import main

if __name__ == "__main__":
    main()
