-- Schema version 8: members entering a search's front, A/B-timed during the search (race_pairs):
-- one verdict per run and variant, so that a resumed run keeps the members it raced out. The
-- runs themselves are in ab_runs.
CREATE TABLE front_timings (
  run_id          INTEGER NOT NULL REFERENCES runs(id),
  variant_hash    TEXT NOT NULL,
  generation      INTEGER NOT NULL,    -- timed after this generation
  measure         TEXT NOT NULL,       -- the time measure: computation or total
  pairs           INTEGER NOT NULL,
  time_median     REAL NOT NULL,       -- gain %, mean over the training cases
  time_lo         REAL NOT NULL,       -- its 95 % bootstrap interval
  time_hi         REAL NOT NULL,
  accuracy_median REAL NOT NULL,
  accuracy_lo     REAL NOT NULL,
  accuracy_hi     REAL NOT NULL,
  raced_out       INTEGER NOT NULL,    -- 1: slower beyond noise, or failed: out of the front
  failure         TEXT,                -- why the variant failed when timed
  PRIMARY KEY (run_id, variant_hash)
);
