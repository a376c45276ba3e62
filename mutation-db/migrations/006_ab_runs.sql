-- Schema version 6: interleaved A/B runs (kf-patch confirm), every run kept: reference and
-- variant back to back, pair after pair, so that a claimed gain can be checked later.
CREATE TABLE ab_runs (
  variant_hash TEXT NOT NULL,
  case_name    TEXT NOT NULL,
  pair         INTEGER NOT NULL,
  arm          TEXT NOT NULL,          -- reference or variant
  metrics      TEXT NOT NULL,          -- JSON: frames, tracked, accuracy, pipelines{}
  run_s        REAL NOT NULL,
  load         REAL NOT NULL,
  created_at   TEXT NOT NULL
);
CREATE INDEX ab_runs_by_variant ON ab_runs(variant_hash, case_name);
