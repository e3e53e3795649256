import sys

from activecab.cli import main

sys.exit(main())
