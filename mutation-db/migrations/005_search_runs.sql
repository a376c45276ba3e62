-- Schema version 5: search runs, stored as they happen so that a killed run resumes.
CREATE TABLE runs (
  id         INTEGER PRIMARY KEY,
  method     TEXT NOT NULL,            -- novelty, objective, random
  seed       INTEGER NOT NULL,
  settings   TEXT NOT NULL,            -- JSON of every setting the run uses
  folder     TEXT NOT NULL,
  started_at TEXT NOT NULL
);
-- One row per completed generation: the state a resumed run continues from.
CREATE TABLE generations (
  run_id       INTEGER NOT NULL REFERENCES runs(id),
  generation   INTEGER NOT NULL,
  evaluated    TEXT NOT NULL,          -- JSON: the individuals evaluated, with gains and descriptors
  archive      TEXT NOT NULL,          -- JSON: the novelty archive after this generation
  next         TEXT NOT NULL,          -- JSON: the patches of the next population
  rng_state    TEXT NOT NULL,          -- the generator after making `next`
  evaluations  INTEGER NOT NULL,       -- evaluations run so far (cache hits excluded)
  cache_hits   INTEGER NOT NULL,
  completed_at TEXT NOT NULL,
  PRIMARY KEY (run_id, generation)
);
-- Every individual of every generation, for queries and reports.
CREATE TABLE individuals (
  run_id       INTEGER NOT NULL REFERENCES runs(id),
  generation   INTEGER NOT NULL,
  slot         INTEGER NOT NULL,
  patch        TEXT NOT NULL,
  variant_hash TEXT NOT NULL,
  outcome      TEXT NOT NULL,
  ext_gain     REAL,
  ate_gain     REAL,
  novelty      REAL,
  PRIMARY KEY (run_id, generation, slot)
);
