-- Schema version 7: expression-level mutation points (numeric literals, binary operators),
-- each inside an indexed statement; literal and operator edits name them by id.
CREATE TABLE sites (
  id           TEXT PRIMARY KEY,
  file_id      INTEGER NOT NULL REFERENCES files(id),
  function_id  INTEGER NOT NULL REFERENCES functions(id),
  statement_id TEXT NOT NULL REFERENCES statements(id),
  kind         TEXT NOT NULL CHECK (kind IN ('literal', 'operator')),
  type         TEXT NOT NULL,
  begin_offset INTEGER NOT NULL,
  end_offset   INTEGER NOT NULL,
  line         INTEGER NOT NULL,
  col          INTEGER NOT NULL,
  text         TEXT NOT NULL
);
CREATE INDEX sites_statement ON sites(statement_id);
