-- kfgi mutation database, schema version 1: the statement index of a target.
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
-- Every indexed source file, with its bytes: patches splice these, never the files on disk.
CREATE TABLE files (
  id        INTEGER PRIMARY KEY,
  path      TEXT NOT NULL UNIQUE,     -- relative to the project root
  hash      TEXT NOT NULL,            -- FNV-1a 64 of the content, hex
  content   BLOB NOT NULL,
  indexed_at TEXT NOT NULL
);
CREATE TABLE functions (
  id          INTEGER PRIMARY KEY,
  file_id     INTEGER NOT NULL REFERENCES files(id) ON DELETE CASCADE,
  name        TEXT NOT NULL,          -- qualified name
  kernel      TEXT NOT NULL,          -- from the target config; '' when not a kernel
  pipeline    TEXT NOT NULL,          -- from the target config; '' when unmapped
  return_type TEXT NOT NULL,
  body_begin  INTEGER NOT NULL,
  body_end    INTEGER NOT NULL
);
CREATE TABLE statements (
  id          TEXT PRIMARY KEY,       -- stable: content and position in the function
  file_id     INTEGER NOT NULL REFERENCES files(id) ON DELETE CASCADE,
  function_id INTEGER NOT NULL REFERENCES functions(id) ON DELETE CASCADE,
  kind        TEXT NOT NULL,          -- expr, decl, return, break, continue, if, for, while, do, switch, compound, null, other
  slot        TEXT NOT NULL,          -- stmt, cond, for_init, for_cond, for_inc
  begin_offset INTEGER NOT NULL,      -- byte range [begin, end), the ';' included for stmt slots
  end_offset  INTEGER NOT NULL,
  line_begin  INTEGER NOT NULL, col_begin INTEGER NOT NULL,
  line_end    INTEGER NOT NULL, col_end INTEGER NOT NULL,
  text        TEXT NOT NULL,
  parent_id   TEXT,                   -- enclosing indexed statement, NULL at the top of a body
  scope_begin INTEGER NOT NULL,       -- the compound statement (or for header) it sits in
  nesting     INTEGER NOT NULL,       -- compound statements around it within the function
  loop_depth  INTEGER NOT NULL,
  in_switch   INTEGER NOT NULL,
  needs_loop  INTEGER NOT NULL,       -- holds a break/continue that needs an enclosing loop
  has_return  INTEGER NOT NULL
);
CREATE INDEX statements_function ON statements(function_id, begin_offset);
-- Local variables and parameters: where each is declared and where its name is visible.
CREATE TABLE declarations (
  id           INTEGER PRIMARY KEY,
  function_id  INTEGER NOT NULL REFERENCES functions(id) ON DELETE CASCADE,
  statement_id TEXT,                  -- the declaring statement (NULL for parameters)
  name         TEXT NOT NULL,
  type         TEXT NOT NULL,
  decl_key     TEXT NOT NULL,         -- file:offset of the declaration
  scope_begin  INTEGER NOT NULL,      -- the scope (compound or for) that holds it
  visible_from INTEGER NOT NULL,      -- byte offset where the name becomes visible
  visible_to   INTEGER NOT NULL
);
CREATE INDEX declarations_function ON declarations(function_id);
-- Names each statement uses that are declared outside it (locals, parameters, globals).
CREATE TABLE uses (
  statement_id TEXT NOT NULL REFERENCES statements(id) ON DELETE CASCADE,
  name         TEXT NOT NULL,
  type         TEXT NOT NULL,
  decl_key     TEXT NOT NULL,
  is_local     INTEGER NOT NULL       -- 1: a local or parameter of the statement's function
);
CREATE INDEX uses_statement ON uses(statement_id);
-- Names each statement declares at its own level (visible to later statements).
CREATE TABLE declares (
  statement_id TEXT NOT NULL REFERENCES statements(id) ON DELETE CASCADE,
  name         TEXT NOT NULL,
  type         TEXT NOT NULL,
  decl_key     TEXT NOT NULL
);
CREATE INDEX declares_statement ON declares(statement_id);
