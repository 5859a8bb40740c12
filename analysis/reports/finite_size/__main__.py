from saltation.analysis.reports.finite_size.write import main

raise SystemExit(main())
