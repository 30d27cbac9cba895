import sys

from mjctl.cli import main

sys.exit(main())
