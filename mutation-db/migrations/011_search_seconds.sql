-- Schema version 11: the search's own seconds up to the end of each generation, summed over the
-- processes that ran it (a run resumed twice counts its three pieces), so that a time limit holds
-- for the run, not for each piece. Generations stored before count 0 (their pieces are unknown).
ALTER TABLE generations ADD COLUMN search_seconds REAL NOT NULL DEFAULT 0;
