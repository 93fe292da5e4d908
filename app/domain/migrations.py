"""The study database's schema, as the migrations that build it: ``PRAGMA user_version`` i is the
file after migrations 0..i−1 (:class:`app.domain.store.Store` applies the missing ones in one
transaction, after a ``.bak`` copy of the file).

Example:
    >>> len(MIGRATIONS) >= 6 and "CREATE TABLE study" in MIGRATIONS[5]
    True
"""

from __future__ import annotations

# Migration i (0-based) moves the file from user_version i to i + 1. Append, never edit.
MIGRATIONS: tuple[str, ...] = (
    """
    CREATE TABLE participants (
        participant TEXT PRIMARY KEY,
        number INTEGER NOT NULL UNIQUE,
        created_at REAL NOT NULL,
        mode TEXT NOT NULL,
        training_scenario TEXT,
        step TEXT NOT NULL,
        scenario TEXT,
        context_json TEXT,
        weights_json TEXT NOT NULL,
        plan_id INTEGER,
        step_started_at REAL NOT NULL,
        revision INTEGER NOT NULL,
        updated_at REAL NOT NULL
    );
    CREATE TABLE demonstrations (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, experiment TEXT, step TEXT NOT NULL, scenario TEXT,
        kind TEXT NOT NULL, purpose TEXT NOT NULL, learned INTEGER NOT NULL, weights_id INTEGER,
        n_samples INTEGER NOT NULL, duration_s REAL NOT NULL, length_m REAL NOT NULL,
        context_json TEXT NOT NULL, trajectory_json TEXT NOT NULL
    );
    CREATE TABLE weights (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, step TEXT NOT NULL, scenario TEXT, reason TEXT NOT NULL,
        part TEXT, demonstration_id INTEGER, weights_json TEXT NOT NULL
    );
    CREATE TABLE plans (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, experiment TEXT, step TEXT NOT NULL, scenario TEXT,
        source TEXT NOT NULL, position INTEGER, weights_id INTEGER,
        duration_s REAL NOT NULL, length_m REAL NOT NULL, distance_error REAL,
        feature_errors_json TEXT, context_json TEXT NOT NULL, plan_json TEXT NOT NULL
    );
    CREATE TABLE executions (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, step TEXT NOT NULL, scenario TEXT, plan_id INTEGER NOT NULL,
        metrics_json TEXT NOT NULL
    );
    CREATE TABLE likert (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, experiment TEXT, step TEXT NOT NULL, scenario TEXT,
        plan_id INTEGER NOT NULL, statement TEXT NOT NULL, value INTEGER NOT NULL
    );
    CREATE TABLE tlx (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, experiment TEXT, step TEXT NOT NULL,
        mental REAL NOT NULL, physical REAL NOT NULL, temporal REAL NOT NULL,
        performance REAL NOT NULL, effort REAL NOT NULL, frustration REAL NOT NULL
    );
    CREATE TABLE events (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, step TEXT NOT NULL, scenario TEXT, kind TEXT NOT NULL,
        detail_json TEXT NOT NULL
    );
    """,
    # v2: per-scenario effort summary (feedback counts, interaction time) and lookup indexes
    """
    CREATE TABLE feedback (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, experiment TEXT NOT NULL, scenario TEXT NOT NULL,
        feedback_count INTEGER NOT NULL, corrections INTEGER NOT NULL,
        velocity_demonstrations INTEGER NOT NULL, plans INTEGER NOT NULL,
        demonstration_time_s REAL NOT NULL, interaction_time_s REAL NOT NULL
    );
    CREATE INDEX demonstrations_by_participant ON demonstrations (participant, id);
    CREATE INDEX weights_by_participant ON weights (participant, id);
    CREATE INDEX plans_by_participant ON plans (participant, id);
    CREATE INDEX likert_by_participant ON likert (participant, plan_id);
    CREATE INDEX events_by_participant ON events (participant, id);
    """,
    # v3: participant IDs the experimenter created before anyone signed in with them
    """
    CREATE TABLE roster (
        participant TEXT PRIMARY KEY,
        created_at REAL NOT NULL,
        training_scenario TEXT
    );
    """,
    # v4: which prefteach made the file (meta) and each participant's session
    """
    CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT);
    ALTER TABLE participants ADD COLUMN prefteach_version TEXT;
    ALTER TABLE participants ADD COLUMN git_commit TEXT;
    """,
    # v5: comparison questions asked and answered (an undone answer keeps its row, marked undone)
    """
    CREATE TABLE comparisons (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, step TEXT NOT NULL, scenario TEXT, context_json TEXT NOT NULL,
        part TEXT NOT NULL, feature_set TEXT NOT NULL, information_gain REAL NOT NULL,
        a_json TEXT NOT NULL, b_json TEXT NOT NULL, answer TEXT, answered_at REAL,
        time_to_answer_s REAL, undone INTEGER NOT NULL DEFAULT 0, undone_at REAL
    );
    CREATE INDEX comparisons_by_participant ON comparisons (participant, id);
    """,
    # v6: the study file the database belongs to (recorded by stored_study), and each participant's
    # condition (between subjects) and order of conditions (comma-separated)
    """
    CREATE TABLE study (id INTEGER PRIMARY KEY CHECK (id = 1), text TEXT NOT NULL, sha256 TEXT NOT NULL,
        recorded_at REAL NOT NULL);
    ALTER TABLE participants ADD COLUMN condition TEXT;
    ALTER TABLE participants ADD COLUMN condition_order TEXT;
    """,
    # v7: pushes during execution (an undone push keeps its row, marked undone)
    """
    CREATE TABLE pushes (
        id INTEGER PRIMARY KEY, participant TEXT NOT NULL REFERENCES participants,
        created_at REAL NOT NULL, step TEXT NOT NULL, scenario TEXT, plan_id INTEGER,
        time_in_motion_s REAL NOT NULL, time_in_plan_s REAL NOT NULL, duration_s REAL NOT NULL,
        dt_s REAL NOT NULL, force_json TEXT NOT NULL, force_across_n REAL NOT NULL,
        force_along_n REAL NOT NULL, understood_json TEXT NOT NULL, segment_json TEXT NOT NULL,
        weights_before_json TEXT NOT NULL, weights_after_json TEXT NOT NULL,
        plan_before_json TEXT NOT NULL, plan_after_id INTEGER, plan_after_json TEXT NOT NULL,
        undone INTEGER NOT NULL DEFAULT 0, undone_at REAL
    );
    CREATE INDEX pushes_by_participant ON pushes (participant, id);
    """,
)
