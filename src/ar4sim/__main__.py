"""`python -m ar4sim` is the `ar4sim` command."""

from ar4sim.cli.main import main

raise SystemExit(main())
