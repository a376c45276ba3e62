-- Schema version 2: what the indexer could not index, and every file version ever indexed.
CREATE TABLE skipped (
  id     INTEGER PRIMARY KEY,
  file   TEXT NOT NULL,
  line   INTEGER NOT NULL,
  reason TEXT NOT NULL
);
-- Never deleted: a patch made against an older version of a file can be recognised as stale
-- (its file hash is here but is not the current one) and its text recovered.
CREATE TABLE file_versions (
  path       TEXT NOT NULL,
  hash       TEXT NOT NULL,
  content    BLOB NOT NULL,
  first_indexed_at TEXT NOT NULL,
  PRIMARY KEY (path, hash)
);
INSERT OR IGNORE INTO file_versions(path, hash, content, first_indexed_at)
  SELECT path, hash, content, indexed_at FROM files;
