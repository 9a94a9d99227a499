"""One module per ``srwnn`` subcommand (see :mod:`srwnn.cli`)."""
