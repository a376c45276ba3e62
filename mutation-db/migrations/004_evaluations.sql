-- Schema version 4: evaluations. A variant is keyed by the content hash of its sources, so
-- the same code is built and run once, whatever patch produced it.
CREATE TABLE variants (
  hash          TEXT PRIMARY KEY,
  patch         TEXT NOT NULL,        -- the first patch that produced this code
  build_outcome TEXT NOT NULL,        -- ok or build_failed
  build_detail  TEXT NOT NULL,        -- first compiler error when it failed
  compile_s     REAL NOT NULL,
  link_s        REAL NOT NULL,
  created_at    TEXT NOT NULL
);
CREATE TABLE case_results (
  variant_hash TEXT NOT NULL,
  case_name    TEXT NOT NULL,
  outcome      TEXT NOT NULL,         -- ok timeout crashed bad_exit bad_metrics too_many_untracked
  detail       TEXT NOT NULL,
  metrics      TEXT NOT NULL,         -- JSON: frames, tracked, accuracy, pipelines{}
  run_s        REAL NOT NULL,
  load         REAL NOT NULL,         -- 1-minute load average when it ran
  sandbox      TEXT NOT NULL,         -- how it was contained
  created_at   TEXT NOT NULL,
  PRIMARY KEY (variant_hash, case_name)
);
-- The unmodified target, measured again and again: gains are taken against recent medians.
CREATE TABLE reference_runs (
  id         INTEGER PRIMARY KEY,
  case_name  TEXT NOT NULL,
  metrics    TEXT NOT NULL,
  run_s      REAL NOT NULL,
  load       REAL NOT NULL,
  created_at TEXT NOT NULL
);
CREATE INDEX reference_runs_case ON reference_runs(case_name, id);
