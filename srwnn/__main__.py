from srwnn.cli import main

raise SystemExit(main())
