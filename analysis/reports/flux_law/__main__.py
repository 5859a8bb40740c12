from saltation.analysis.reports.flux_law.write import main

raise SystemExit(main())
