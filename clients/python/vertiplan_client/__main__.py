"""python3 -m vertiplan_client {submit,status,cancel,result,list} ..."""

import sys

from .cli import main

sys.exit(main())
