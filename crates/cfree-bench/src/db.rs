//! The benchmark database of `cfree bench`: SQLite in the schema OMPL's
//! `ompl_benchmark_statistics.py` writes and Planner Arena reads, so either opens it as it is.
//!
//! | table | columns | one row per |
//! |---|---|---|
//! | `experiments` | id, name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup, then the experiment properties (`benchmark`) | (benchmark, problem): `name` is the problem, as Planner Arena shows it |
//! | `plannerConfigs` | id, name (`geometric_` + the config's name), settings | distinct (name, settings) |
//! | `runs` | id, experimentid, plannerid, then [`RUN_COLUMNS`] | (experiment, planner config, seed): a unique index |
//! | `progress` | runid, time, best_cost | none yet: cfree's planners report no intermediate progress |
//! | `enums` | name, value, description | the `status` values, as OMPL's `PlannerStatus` names them ([`STATUS`]) |
//!
//! Column types are the ones OMPL's script dispatches its plots on (`REAL`, `INTEGER`,
//! `BOOLEAN`, `ENUM`; `TEXT` columns are not plotted). Opening a database that OMPL wrote
//! adds the columns cfree needs (as OMPL's script does with `ALTER TABLE … ADD`), so
//! cfree's runs can sit next to OMPL's. Each run is one transaction: a killed process
//! leaves every finished run and no partial one.
//!
//! The file is in SQLite's write-ahead-log mode with `synchronous = NORMAL`: a commit is a
//! write to `out.db-wal`, synced at checkpoints; closing the database folds the log back
//! into the file (copy `out.db` only after `cfree bench` has finished, or copy the `-wal`
//! file with it). Cost: one `INSERT` and one `UPDATE` in a transaction per run, tens of
//! microseconds; nothing during planning.

use crate::BenchError;
use rusqlite::types::Value;
use rusqlite::{params, Connection, OptionalExtension};
use std::collections::HashSet;

/// OMPL's `PlannerStatus` values and descriptions (`enums` rows with name `status`).
pub const STATUS: [&str; 10] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
];

/// `status` of a run that returned no path within its limits.
pub const TIMEOUT: i64 = 4;
/// `status` of a solved run.
pub const EXACT_SOLUTION: i64 = 6;
/// `status` of a run whose planning returned an error or panicked.
pub const CRASH: i64 = 7;
/// `status` of a run stopped by the memory or vertex limit before it found a path.
pub const ABORT: i64 = 8;
/// `status` of a run whose start is in collision.
pub const INVALID_START: i64 = 1;
/// `status` of a run whose goal is in collision.
pub const INVALID_GOAL: i64 = 2;

/// The per-run columns of `runs`, in order, with their types. Names are OMPL's (its
/// properties with spaces as underscores), then cfree's own.
pub const RUN_COLUMNS: [(&str, &str); 20] = [
    ("time", "REAL"),
    ("memory", "REAL"),
    ("status", "ENUM"),
    ("solved", "BOOLEAN"),
    ("approximate_solution", "BOOLEAN"),
    ("solution_length", "REAL"),
    ("solution_clearance", "REAL"),
    ("solution_segments", "INTEGER"),
    ("simplified_solution_length", "REAL"),
    ("simplified_solution_clearance", "REAL"),
    ("simplified_solution_segments", "INTEGER"),
    ("graph_states", "INTEGER"),
    ("graph_motions", "INTEGER"),
    ("iterations", "INTEGER"),
    ("collision_checks", "INTEGER"),
    ("nn_queries", "INTEGER"),
    ("seed", "INTEGER"),
    ("sampler", "TEXT"),
    ("engine", "TEXT"),
    ("validation", "TEXT"),
];

/// One run's row of `runs`: the values of [`RUN_COLUMNS`], in order (`None` = NULL).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunRow {
    /// Wall-clock seconds of planning, path simplification included.
    pub time: f64,
    /// Peak resident memory growth during the run, MB (`None` where it cannot be measured).
    pub memory: Option<f64>,
    /// An index into [`STATUS`].
    pub status: i64,
    pub solved: bool,
    pub solution_length: Option<f64>,
    pub solution_clearance: Option<f64>,
    pub solution_segments: Option<i64>,
    pub simplified_solution_length: Option<f64>,
    pub simplified_solution_clearance: Option<f64>,
    pub simplified_solution_segments: Option<i64>,
    pub graph_states: Option<i64>,
    pub graph_motions: Option<i64>,
    pub iterations: Option<i64>,
    pub collision_checks: Option<i64>,
    pub nn_queries: Option<i64>,
    pub seed: i64,
    pub sampler: String,
    pub engine: String,
    pub validation: String,
}

fn real(x: Option<f64>) -> Value {
    match x {
        Some(v) if v.is_finite() => Value::Real(v),
        _ => Value::Null,
    }
}

fn int(x: Option<i64>) -> Value {
    x.map_or(Value::Null, Value::Integer)
}

impl RunRow {
    /// The values, in the order of [`RUN_COLUMNS`].
    pub fn values(&self) -> [Value; RUN_COLUMNS.len()] {
        [
            real(Some(self.time)),
            real(self.memory),
            Value::Integer(self.status),
            Value::Integer(self.solved as i64),
            Value::Integer(0),
            real(self.solution_length),
            real(self.solution_clearance),
            int(self.solution_segments),
            real(self.simplified_solution_length),
            real(self.simplified_solution_clearance),
            int(self.simplified_solution_segments),
            int(self.graph_states),
            int(self.graph_motions),
            int(self.iterations),
            int(self.collision_checks),
            int(self.nn_queries),
            Value::Integer(self.seed),
            Value::Text(self.sampler.clone()),
            Value::Text(self.engine.clone()),
            Value::Text(self.validation.clone()),
        ]
    }
}

/// What an `experiments` row says (one per benchmark and problem).
#[derive(Debug, Clone)]
pub struct Experiment {
    /// The problem's name (Planner Arena's "motion planning problem").
    pub name: String,
    /// The benchmark config's `name` (the experiment property `benchmark`).
    pub benchmark: String,
    pub timelimit: f64,
    /// MB; 0 = none.
    pub memorylimit: f64,
    pub runcount: i64,
    pub version: String,
    pub hostname: String,
    pub cpuinfo: String,
    pub date: String,
    pub seed: String,
    pub setup: String,
}

/// An open benchmark database.
pub struct Db {
    conn: Connection,
    path: String,
}

fn db_err(path: &str, e: rusqlite::Error) -> BenchError {
    BenchError(format!("--db '{path}': {e}"))
}

const SCHEMA: &str = "
PRAGMA foreign_keys = ON;
CREATE TABLE IF NOT EXISTS experiments
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512),
    totaltime REAL, timelimit REAL, memorylimit REAL, runcount INTEGER,
    version VARCHAR(128), hostname VARCHAR(1024), cpuinfo TEXT,
    date DATETIME, seed VARCHAR(24), setup TEXT);
CREATE TABLE IF NOT EXISTS plannerConfigs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, name VARCHAR(512) NOT NULL, settings TEXT);
CREATE TABLE IF NOT EXISTS enums
    (name VARCHAR(512), value INTEGER, description TEXT, PRIMARY KEY (name, value));
CREATE TABLE IF NOT EXISTS runs
    (id INTEGER PRIMARY KEY AUTOINCREMENT, experimentid INTEGER, plannerid INTEGER,
    FOREIGN KEY (experimentid) REFERENCES experiments(id) ON DELETE CASCADE,
    FOREIGN KEY (plannerid) REFERENCES plannerConfigs(id) ON DELETE CASCADE);
CREATE TABLE IF NOT EXISTS progress
    (runid INTEGER, time REAL, PRIMARY KEY (runid, time),
    FOREIGN KEY (runid) REFERENCES runs(id) ON DELETE CASCADE);
";

impl Db {
    /// Opens (or creates) the database at `path` and brings its schema up to what cfree
    /// writes: the five tables, the missing columns, the `status` enum and the unique index
    /// on (experimentid, plannerid, seed) that makes a resumed benchmark skip recorded runs.
    pub fn open(path: &str) -> Result<Db, BenchError> {
        let conn = Connection::open(path).map_err(|e| db_err(path, e))?;
        let db = Db { conn, path: path.to_string() };
        db.migrate().map_err(|e| db_err(path, e))?;
        Ok(db)
    }

    fn columns(&self, table: &str) -> rusqlite::Result<HashSet<String>> {
        let mut st = self.conn.prepare(&format!("PRAGMA table_info({table})"))?;
        let names = st.query_map([], |r| r.get::<_, String>(1))?;
        names.collect()
    }

    fn add_columns(&self, table: &str, cols: &[(&str, &str)]) -> rusqlite::Result<()> {
        let have = self.columns(table)?;
        for (name, ty) in cols {
            if !have.contains(*name) {
                self.conn.execute(&format!("ALTER TABLE {table} ADD {name} {ty}"), [])?;
            }
        }
        Ok(())
    }

    fn migrate(&self) -> rusqlite::Result<()> {
        self.conn.busy_timeout(std::time::Duration::from_secs(10))?;
        // Write-ahead log, synced at checkpoints only: a commit costs no fsync (measured in
        // bench/results/bench-db-2026-12-17.md), a killed process loses no committed run, and
        // a power cut can lose the last runs but never leaves the file inconsistent.
        self.conn.pragma_update(None, "journal_mode", "WAL")?;
        self.conn.pragma_update(None, "synchronous", "NORMAL")?;
        self.conn.execute_batch(SCHEMA)?;
        self.add_columns("experiments", &[("benchmark", "TEXT")])?;
        self.add_columns("runs", &RUN_COLUMNS)?;
        self.add_columns("progress", &[("best_cost", "REAL")])?;
        self.conn.execute(
            "CREATE UNIQUE INDEX IF NOT EXISTS cfree_run_key ON runs (experimentid, plannerid, seed)",
            [],
        )?;
        for (value, description) in STATUS.iter().enumerate() {
            self.conn.execute(
                "INSERT OR IGNORE INTO enums (name, value, description) VALUES ('status', ?1, ?2)",
                params![value as i64, description],
            )?;
        }
        Ok(())
    }

    /// The id of the experiment of `e.benchmark` and `e.name`, inserted if new; an existing
    /// one gets `e`'s run count, version, setup and cpuinfo (the last run's worker count; its date and total time stay). An
    /// existing one recorded under other limits is an error: its runs would not compare.
    pub fn experiment(&self, e: &Experiment) -> Result<i64, BenchError> {
        let f = || -> rusqlite::Result<Option<(i64, f64, f64)>> {
            self.conn
                .query_row(
                    "SELECT id, timelimit, memorylimit FROM experiments WHERE name = ?1 AND benchmark = ?2 ORDER BY id LIMIT 1",
                    params![e.name, e.benchmark],
                    |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)),
                )
                .optional()
        };
        if let Some((id, time, memory)) = f().map_err(|err| db_err(&self.path, err))? {
            if time != e.timelimit || memory != e.memorylimit {
                return Err(BenchError(format!(
                    "--db '{}': benchmark '{}' recorded problem '{}' with time_limit {time} and memory_limit {memory} \
                     (the config says {} and {}): rename the benchmark or write another database",
                    self.path, e.benchmark, e.name, e.timelimit, e.memorylimit
                )));
            }
            self.conn
                .execute(
                    "UPDATE experiments SET runcount = ?2, version = ?3, setup = ?4, cpuinfo = ?5 WHERE id = ?1",
                    params![id, e.runcount, e.version, e.setup, e.cpuinfo],
                )
                .map_err(|err| db_err(&self.path, err))?;
            return Ok(id);
        }
        let f = || -> rusqlite::Result<i64> {
            self.conn.execute(
                "INSERT INTO experiments (name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup, benchmark)
                 VALUES (?1, 0.0, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
                params![
                    e.name,
                    e.timelimit,
                    e.memorylimit,
                    e.runcount,
                    e.version,
                    e.hostname,
                    e.cpuinfo,
                    e.date,
                    e.seed,
                    e.setup,
                    e.benchmark
                ],
            )?;
            Ok(self.conn.last_insert_rowid())
        };
        f().map_err(|err| db_err(&self.path, err))
    }

    /// The id of the planner config (`name`, `settings`), inserted if new.
    pub fn planner_config(&self, name: &str, settings: &str) -> Result<i64, BenchError> {
        let f = || -> rusqlite::Result<i64> {
            let id: Option<i64> = self
                .conn
                .query_row(
                    "SELECT id FROM plannerConfigs WHERE name = ?1 AND settings = ?2 ORDER BY id LIMIT 1",
                    params![name, settings],
                    |r| r.get(0),
                )
                .optional()?;
            if let Some(id) = id {
                return Ok(id);
            }
            self.conn.execute(
                "INSERT INTO plannerConfigs (name, settings) VALUES (?1, ?2)",
                params![name, settings],
            )?;
            Ok(self.conn.last_insert_rowid())
        };
        f().map_err(|err| db_err(&self.path, err))
    }

    /// The seeds already recorded for (experiment, planner config).
    pub fn recorded_seeds(&self, experiment: i64, planner: i64) -> Result<HashSet<i64>, BenchError> {
        let f = || -> rusqlite::Result<HashSet<i64>> {
            let mut st = self.conn.prepare(
                "SELECT seed FROM runs WHERE experimentid = ?1 AND plannerid = ?2 AND seed IS NOT NULL",
            )?;
            let seeds = st.query_map(params![experiment, planner], |r| r.get::<_, i64>(0))?;
            seeds.collect()
        };
        f().map_err(|err| db_err(&self.path, err))
    }

    /// Records one run and adds `elapsed` seconds to its experiment's total time, in one
    /// transaction. A run whose key (experiment, planner config, seed) is in the database
    /// already (another `cfree bench` on the same file recorded it meanwhile) is left as it
    /// is: `Ok(false)`.
    pub fn record(
        &mut self,
        experiment: i64,
        planner: i64,
        run: &RunRow,
        elapsed: f64,
    ) -> Result<bool, BenchError> {
        let names: Vec<&str> = RUN_COLUMNS.iter().map(|(n, _)| *n).collect();
        let sql = format!(
            "INSERT OR IGNORE INTO runs (experimentid, plannerid, {}) VALUES (?1, ?2, {})",
            names.join(", "),
            (3..3 + names.len()).map(|i| format!("?{i}")).collect::<Vec<_>>().join(", ")
        );
        let mut values = vec![Value::Integer(experiment), Value::Integer(planner)];
        values.extend(run.values());
        let path = self.path.clone();
        let f = |conn: &mut Connection| -> rusqlite::Result<bool> {
            let tx = conn.transaction()?;
            if tx.execute(&sql, rusqlite::params_from_iter(values.iter()))? == 0 {
                return Ok(false);
            }
            tx.execute(
                "UPDATE experiments SET totaltime = totaltime + ?2 WHERE id = ?1",
                params![experiment, elapsed],
            )?;
            tx.commit()?;
            Ok(true)
        };
        f(&mut self.conn).map_err(|err| db_err(&path, err))
    }

    /// (runs, solved, median time in seconds) of (experiment, planner config), every run
    /// recorded so far counted.
    pub fn summary(&self, experiment: i64, planner: i64) -> Result<(usize, usize, Option<f64>), BenchError> {
        let f = || -> rusqlite::Result<(usize, usize, Option<f64>)> {
            let mut st = self
                .conn
                .prepare("SELECT time, solved FROM runs WHERE experimentid = ?1 AND plannerid = ?2")?;
            let rows = st.query_map(params![experiment, planner], |r| {
                Ok((r.get::<_, Option<f64>>(0)?, r.get::<_, Option<i64>>(1)?))
            })?;
            let rows: Vec<(Option<f64>, Option<i64>)> = rows.collect::<rusqlite::Result<_>>()?;
            let solved = rows.iter().filter(|(_, s)| *s == Some(1)).count();
            let mut times: Vec<f64> = rows.iter().filter_map(|(t, _)| *t).collect();
            times.sort_by(f64::total_cmp);
            let median = match times.len() {
                0 => None,
                n if n % 2 == 1 => Some(times[n / 2]),
                n => Some(0.5 * (times[n / 2 - 1] + times[n / 2])),
            };
            Ok((rows.len(), solved, median))
        };
        f().map_err(|err| db_err(&self.path, err))
    }
}

impl Db {
    /// The experiment `experiment` in OMPL's benchmark log format (what
    /// `ompl::tools::Benchmark` writes and `ompl_benchmark_statistics.py` reads): the
    /// experiment's columns, the `status` enum, then per planner config its settings, the
    /// run properties and one line per run (NULL as an empty field). Reading it with OMPL's
    /// script gives the same experiment, planner names and runs; the settings become one
    /// `key = value` line each. Names with spaces have them replaced by `_` (OMPL reads the
    /// experiment name as one word).
    pub fn ompl_log(&self, experiment: i64) -> Result<String, BenchError> {
        self.ompl_log_inner(experiment).map_err(|e| db_err(&self.path, e))
    }

    fn ompl_log_inner(&self, experiment: i64) -> rusqlite::Result<String> {
        use std::fmt::Write;
        type Head = (String, f64, f64, f64, i64, String, String, String, String, String, String, String);
        let h: Head = self.conn.query_row(
            "SELECT name, totaltime, timelimit, memorylimit, runcount, version, hostname, cpuinfo, date, seed, setup, benchmark \
             FROM experiments WHERE id = ?1",
            params![experiment],
            |r| {
                Ok((
                    r.get(0)?,
                    r.get(1)?,
                    r.get(2)?,
                    r.get(3)?,
                    r.get(4)?,
                    r.get(5)?,
                    r.get(6)?,
                    r.get(7)?,
                    r.get(8)?,
                    r.get(9)?,
                    r.get(10)?,
                    r.get(11)?,
                ))
            },
        )?;
        let word = |s: &str| s.split_whitespace().collect::<Vec<_>>().join("_");
        let (lib, version) = h.5.split_once(' ').unwrap_or(("cfree", &h.5));
        let mut out = String::new();
        let _ = writeln!(out, "{lib} version {version}");
        let _ = writeln!(out, "Experiment {}", word(&h.0));
        let _ = writeln!(out, "1 experiment properties\nbenchmark TEXT = {}", h.11.replace('\n', " "));
        let _ = writeln!(out, "Running on {}", word(&h.6));
        let _ = writeln!(out, "Starting at {}", h.8);
        let _ = writeln!(out, "<<<|\n{}\n|>>>", h.10.trim_end());
        let _ = writeln!(out, "<<<|\n{}\n|>>>", h.7.trim_end());
        let _ = writeln!(out, "{} is the random seed", h.9);
        let _ = writeln!(out, "{} seconds per run", h.2);
        let _ = writeln!(out, "{} MB per run", h.3);
        let _ = writeln!(out, "{} runs per planner", h.4);
        let _ = writeln!(out, "{} seconds spent to collect the data", h.1);
        let _ = writeln!(out, "1 enum type\nstatus|{}", STATUS.join("|"));
        let mut st = self.conn.prepare(
            "SELECT DISTINCT p.id, p.name, p.settings FROM plannerConfigs p JOIN runs r ON r.plannerid = p.id \
             WHERE r.experimentid = ?1 ORDER BY p.id",
        )?;
        let planners = st.query_map(params![experiment], |r| {
            Ok((r.get::<_, i64>(0)?, r.get::<_, String>(1)?, r.get::<_, Option<String>>(2)?))
        })?;
        let planners: Vec<(i64, String, Option<String>)> = planners.collect::<rusqlite::Result<_>>()?;
        let _ = writeln!(out, "{} planners", planners.len());
        let names: Vec<&str> = RUN_COLUMNS.iter().map(|c| c.0).collect();
        let sql = format!(
            "SELECT {} FROM runs WHERE experimentid = ?1 AND plannerid = ?2 ORDER BY id",
            names.join(", ")
        );
        for (id, name, settings) in &planners {
            let _ = writeln!(out, "{name}");
            let settings: Vec<String> = settings
                .as_deref()
                .unwrap_or("")
                .split("; ")
                .filter(|s| !s.is_empty())
                .map(|kv| kv.replacen('=', " = ", 1))
                .collect();
            let _ = writeln!(out, "{} common properties", settings.len());
            for s in &settings {
                let _ = writeln!(out, "{s}");
            }
            let _ = writeln!(out, "{} properties for each run", RUN_COLUMNS.len());
            for (n, ty) in RUN_COLUMNS {
                let _ = writeln!(out, "{} {ty}", n.replace('_', " "));
            }
            let mut st = self.conn.prepare(&sql)?;
            let rows = st.query_map(params![experiment, id], |r| {
                (0..RUN_COLUMNS.len())
                    .map(|i| {
                        Ok(match r.get::<_, Value>(i)? {
                            Value::Null => String::new(),
                            Value::Integer(v) => v.to_string(),
                            Value::Real(v) => format!("{v:?}"),
                            Value::Text(t) => t.replace(';', ","),
                            Value::Blob(_) => String::new(),
                        })
                    })
                    .collect::<rusqlite::Result<Vec<String>>>()
            })?;
            let rows: Vec<Vec<String>> = rows.collect::<rusqlite::Result<_>>()?;
            let _ = writeln!(out, "{} runs", rows.len());
            for row in rows {
                for v in row {
                    let _ = write!(out, "{v}; ");
                }
                out.push('\n');
            }
            out.push_str(".\n");
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_has_one_value_per_column_and_nulls_for_non_finite_numbers() {
        let row = RunRow { time: 0.5, solution_length: Some(f64::INFINITY), ..Default::default() };
        let v = row.values();
        assert_eq!(v.len(), RUN_COLUMNS.len());
        assert_eq!(v[0], Value::Real(0.5));
        assert_eq!(v[5], Value::Null);
        let names: HashSet<&str> = RUN_COLUMNS.iter().map(|c| c.0).collect();
        assert_eq!(names.len(), RUN_COLUMNS.len(), "column names are unique");
    }

    #[test]
    fn reopening_keeps_rows_and_keeps_the_first_run_of_a_key() {
        let path = std::env::temp_dir().join(format!("cfree-bench-db-{}.db", std::process::id()));
        let p = path.to_str().unwrap();
        std::fs::remove_file(&path).ok();
        let e = Experiment {
            name: "p".into(),
            benchmark: "b".into(),
            timelimit: 1.0,
            memorylimit: 0.0,
            runcount: 1,
            version: "cfree 0".into(),
            hostname: "h".into(),
            cpuinfo: "c".into(),
            date: "d".into(),
            seed: "0".into(),
            setup: "s".into(),
        };
        let mut db = Db::open(p).unwrap();
        let (x, pl) = (db.experiment(&e).unwrap(), db.planner_config("geometric_RRT", "").unwrap());
        assert!(db.record(x, pl, &RunRow { seed: 3, ..Default::default() }, 0.25).unwrap());
        assert!(!db.record(x, pl, &RunRow { seed: 3, time: 9.0, ..Default::default() }, 0.25).unwrap());
        drop(db);
        let db = Db::open(p).unwrap();
        assert_eq!(db.experiment(&e).unwrap(), x);
        assert_eq!(db.planner_config("geometric_RRT", "").unwrap(), pl);
        assert_eq!(db.recorded_seeds(x, pl).unwrap(), HashSet::from([3]));
        let total: f64 = db.conn.query_row("SELECT totaltime FROM experiments", [], |r| r.get(0)).unwrap();
        assert_eq!(total, 0.25, "the ignored run adds no time");
        let time: f64 = db.conn.query_row("SELECT time FROM runs", [], |r| r.get(0)).unwrap();
        assert_eq!(time, 0.0, "the first run of the key stays");
        std::fs::remove_file(&path).ok();
    }

    #[test]
    fn a_database_ompl_wrote_gets_cfrees_columns_and_keeps_its_rows() {
        let path = std::env::temp_dir().join(format!("cfree-bench-ompl-{}.db", std::process::id()));
        let p = path.to_str().unwrap();
        std::fs::remove_file(&path).ok();
        {
            // What ompl_benchmark_statistics.py creates, with the columns of one OMPL log.
            let c = Connection::open(p).unwrap();
            c.execute_batch(SCHEMA).unwrap();
            c.execute_batch(
                "ALTER TABLE runs ADD time REAL; ALTER TABLE runs ADD status ENUM;
                 INSERT INTO experiments (name, timelimit) VALUES ('omplproblem', 1.0);
                 INSERT INTO plannerConfigs (name, settings) VALUES ('geometric_RRT', 'range 0.1\n;');
                 INSERT INTO runs (experimentid, plannerid, time, status) VALUES (1, 1, 0.5, 6);",
            )
            .unwrap();
        }
        let db = Db::open(p).unwrap();
        let cols = db.columns("runs").unwrap();
        assert!(RUN_COLUMNS.iter().all(|(n, _)| cols.contains(*n)), "{cols:?}");
        assert!(db.columns("experiments").unwrap().contains("benchmark"));
        let row: (f64, i64) =
            db.conn.query_row("SELECT time, status FROM runs", [], |r| Ok((r.get(0)?, r.get(1)?))).unwrap();
        assert_eq!(row, (0.5, 6));
        assert_eq!(
            db.recorded_seeds(1, 1).unwrap(),
            HashSet::new(),
            "OMPL's runs have no seed: none is skipped"
        );
        std::fs::remove_file(&path).ok();
    }
}
