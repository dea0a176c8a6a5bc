"""``python -m h9 ...``: the same as the ``h9`` console script."""

from h9.cli import main

raise SystemExit(main())
