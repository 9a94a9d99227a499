"""Every controller on the same plant, manoeuvres and seeds: tables, report, baselines' C."""
