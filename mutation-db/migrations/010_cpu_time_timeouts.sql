-- Schema version 10: a timeout is the variant's own only when the program had its timeout in CPU
-- time (one held back by the machine's load now runs on, up to four timeouts of wall-clock time).
-- The timeouts stored before were judged by the wall clock alone and may be the machine's load
-- (a slow variant beside other work): dropped, so that each is evaluated again when asked.
DELETE FROM case_results WHERE outcome = 'timeout';
