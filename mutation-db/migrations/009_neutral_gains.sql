-- Schema version 9: the search's two objectives in neutral words (a target's config names them:
-- kfusion's EXT and ATE): the cost gain and the accuracy gain of each individual.
ALTER TABLE individuals RENAME COLUMN ext_gain TO cost_gain;
ALTER TABLE individuals RENAME COLUMN ate_gain TO accuracy_gain;
