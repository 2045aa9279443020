"""Allow ``python -m dihw``."""

from dihw.cli import main

raise SystemExit(main())
