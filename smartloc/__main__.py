"""``python -m smartloc`` runs the command line."""

from smartloc.cli import main

main()
