import sys

from evite.cli import main

sys.exit(main())
