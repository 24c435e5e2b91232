"""What the evaluation scripts share: where things are (paths), the clips and their roles (clips),
running `mocap` jobs in parallel (runner), cached results (cache), the training split's fold priors
(fold_priors) and small statistics (stats); accuracy/ holds scripts/accuracy's parts.

The scripts import it as `mocaplib` from scripts/, the folder Python puts first on the path when
it runs a script there.
"""
