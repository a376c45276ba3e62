-- Schema version 3: the index of every file version ever indexed, kept when a file changes.
-- A patch names statements by id; an id found here but not in `statements` belongs to an older
-- version of its file, so the patch is stale, and the old text and range are still known.
CREATE TABLE statement_history (
  file_path    TEXT NOT NULL,
  file_hash    TEXT NOT NULL,
  statement_id TEXT NOT NULL,
  slot         TEXT NOT NULL,
  kind         TEXT NOT NULL,
  begin_offset INTEGER NOT NULL,
  end_offset   INTEGER NOT NULL,
  text         TEXT NOT NULL,
  PRIMARY KEY (file_hash, statement_id)
);
CREATE INDEX statement_history_id ON statement_history(statement_id);
INSERT OR IGNORE INTO statement_history(file_path, file_hash, statement_id, slot, kind, begin_offset, end_offset, text)
  SELECT f.path, f.hash, s.id, s.slot, s.kind, s.begin_offset, s.end_offset, s.text
  FROM statements s JOIN files f ON f.id = s.file_id;
