/*  run.pl -- runs one bench case on SWI-Prolog and checks its result.

        swipl -q -g main -t halt benches/prolog/run.pl -- WORKLOAD SIZE [first|all|trace]

    Loads golog.pl and WORKLOAD.pl (from this directory), calls workload_setup(SIZE), and
    either finds the first execution of workload_program(SIZE, P) and compares its trace
    with workload_first(SIZE, Expected) (mode first, the default), or counts every
    execution by backtracking and compares the count with workload_count(SIZE, N) (mode
    all). A domain that defines workload_repeat(SIZE, K) is solved K times, each result
    checked. Prints one line:

        case=WORKLOAD/MODE/SIZE impl=swipl result=ok|FAIL actions=A [solutions=N] reps=R time=SECONDS cpu=SECONDS

    where time is the median wall time of the searches (get_time/1 around each do/3 call,
    or around the backtracking loop over it; checks excluded) over R runs, and cpu the same
    for statistics(cputime), the kind of clock (CPU time) the Lua runner uses. A run shorter
    than 1 s is repeated until there are at least 3 runs and they add up to 0.3 s (at most
    1000 runs, as benches/lua/runner.lua does; exactly one run when the environment has
    GOLOG_BENCH_ONCE=1). actions is the length of the first execution (mode first) or the
    total over all executions (mode all). Every run is checked. Exits 0 on ok, 1 on FAIL,
    2 on bad use. Mode trace prints the first execution's trace (in the notation of
    COMPATIBILITY.md) and its length, unchecked and untimed.
*/

:- prolog_load_context(directory, Dir),
   nb_setval(bench_dir, Dir),
   atom_concat(Dir, '/golog.pl', Golog),
   consult(Golog).

main :-
    current_prolog_flag(argv, Argv0),
    ( append(_, ['--'|Argv], Argv0) -> true ; Argv = Argv0 ),
    (   parse_args(Argv, Workload, Size, Mode)
    ->  run_case(Workload, Size, Mode, Ok),
        ( Ok == ok -> halt(0) ; halt(1) )
    ;   format(user_error, "usage: run.pl -- WORKLOAD SIZE [first|all|trace]~n", []),
        halt(2)
    ).

parse_args([W, S], W, Size, first) :- atom_number(S, Size).
parse_args([W, S, M], W, Size, M) :- atom_number(S, Size), memberchk(M, [first, all, trace]).

run_case(Workload, Size, trace, ok) :- !,
    load_workload(Workload, Size, Program),
    (   do(Program, s0, S)
    ->  trace_of(S, Trace), length(Trace, L),
        maplist([A, T]>>format(atom(T), "~w", [A]), Trace, Atoms),
        atomic_list_concat(Atoms, ' ', Text),
        format("~w~n~w actions~n", [Text, L])
    ;   format("no execution~n", [])
    ).
run_case(Workload, Size, Mode, Result) :-
    load_workload(Workload, Size, Program),
    ( catch(workload_repeat(Size, K), _, fail) -> true ; K = 1 ),
    expected(Mode, Size, Expected),
    runs(Mode, Program, K, Expected, 0, 0.0, [], ok, Result, Actions, Solutions, Times),
    length(Times, Reps),
    pairs_keys_values(Times, Walls, Cpus),
    median(Walls, Time),
    median(Cpus, Cpu),
    ( Mode == all -> format(atom(Sol), " solutions=~w", [Solutions]) ; Sol = '' ),
    format("case=~w/~w/~w impl=swipl result=~w actions=~w~w reps=~w time=~6f cpu=~6f~n",
           [Workload, Mode, Size, Result, Actions, Sol, Reps, Time, Cpu]).

load_workload(Workload, Size, Program) :-
    nb_getval(bench_dir, Dir),
    atomic_list_concat([Dir, '/', Workload, '.pl'], Domain),
    consult(Domain),
    workload_setup(Size),
    workload_program(Size, Program).

expected(Mode, Size, Expected) :-
    (   ( Mode == first -> workload_first(Size, Expected) ; workload_count(Size, Expected) ),
        Expected \== none
    ->  true
    ;   format(user_error, "run.pl: no expected result for size ~w in mode ~w~n", [Size, Mode]),
        halt(2)
    ).

/*  runs(...): one run is K searches; a run shorter than 1 s is repeated until there are at
    least 3 runs and they add up to 0.3 s (at most 1000 runs), the rule of
    benches/lua/runner.lua. Every run's result is checked; Times are the runs' search
    times. */
runs(Mode, Program, K, Expected, N0, Spent0, Times0, R0, R, Actions, Solutions, Times) :-
    one_run(Mode, K, Program, Expected, R0, R1, 0, Actions1, none, Solutions1, 0.0-0.0, W-C),
    N1 is N0 + 1,
    Spent is Spent0 + W,
    Times1 = [W-C|Times0],
    last(Times1, First-_),
    (   ( First >= 1.0 ; N1 >= 3, Spent >= 0.3 ; N1 >= 1000 ; getenv('GOLOG_BENCH_ONCE', '1') )
    ->  R = R1, Actions = Actions1, Solutions = Solutions1, Times = Times1
    ;   runs(Mode, Program, K, Expected, N1, Spent, Times1, R1, R, Actions, Solutions, Times)
    ).

median(Times, M) :-
    msort(Times, Sorted), length(Sorted, N),
    (   N mod 2 =:= 1
    ->  I is (N + 1) // 2, nth1(I, Sorted, M)
    ;   I is N // 2, J is I + 1, nth1(I, Sorted, A), nth1(J, Sorted, B), M is (A + B) / 2
    ).

/* One run, mode first: K times the first execution, each compared with the expected
   trace after the clock stops (the check is not timed); T is the searches' time. */
one_run(first, 0, _, _, R, R, A, A, S, S, T, T) :- !.
one_run(first, K, Program, Expected, R0, R, _, A, S0, S, T0, T) :-
    clocks(Start),
    ( do(Program, s0, Sit) -> Found = true ; Found = false ),
    clocks(End),
    add_elapsed(T0, Start, End, T1),
    (   Found == true
    ->  trace_of(Sit, Trace),
        length(Trace, A1),
        ( Trace == Expected -> R1 = R0 ; R1 = 'FAIL' )
    ;   A1 = 0, R1 = 'FAIL'
    ),
    K1 is K - 1,
    one_run(first, K1, Program, Expected, R1, R, A1, A, S0, S, T1, T).

/* One run, mode all: K times every execution, counted by backtracking into do/3. */
one_run(all, 0, _, _, R, R, A, A, S, S, T, T) :- !.
one_run(all, K, Program, Expected, R0, R, _, A, _, S, T0, T) :-
    nb_setval(bench_count, 0),
    nb_setval(bench_actions, 0),
    clocks(Start),
    (   do(Program, s0, Sit),
        situation_length(Sit, 0, L),
        nb_getval(bench_count, C0), C1 is C0 + 1, nb_setval(bench_count, C1),
        nb_getval(bench_actions, A0), A2 is A0 + L, nb_setval(bench_actions, A2),
        fail
    ;   true
    ),
    clocks(End),
    add_elapsed(T0, Start, End, T1),
    nb_getval(bench_count, Count),
    nb_getval(bench_actions, A1),
    ( Count == Expected -> R1 = R0 ; R1 = 'FAIL' ),
    K1 is K - 1,
    one_run(all, K1, Program, Expected, R1, R, A1, A, Count, S, T1, T).

/* Wall time and CPU time, and their sums over the searches of a run. */
clocks(Wall-Cpu) :- get_time(Wall), statistics(cputime, Cpu).
add_elapsed(W0-C0, W1-C1, W2-C2, W-C) :- W is W0 + W2 - W1, C is C0 + C2 - C1.

/* The actions of a situation term, oldest first. */
trace_of(S, Trace) :- trace_of(S, [], Trace).
trace_of(s0, T, T).
trace_of(do(A, S), T0, T) :- trace_of(S, [A|T0], T).

situation_length(s0, L, L).
situation_length(do(_, S), L0, L) :- L1 is L0 + 1, situation_length(S, L1, L).
