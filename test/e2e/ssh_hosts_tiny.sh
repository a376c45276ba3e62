# kf-search's evaluations over GNU Parallel's --sshloginfile on two machines, as hosts would run
# them: two sshd started by this test on the loopback (127.0.0.1 and 127.0.0.2 as two logins,
# keys made here), one job on each at a time. The search's front is the local executor's with
# the same seed, and both hosts evaluated; then a host lost mid-run (its sshd and every process
# below it killed) costs no evaluation and no wrong result: GNU Parallel runs its jobs again on
# the other host, and the run ends with the same front and the same individuals.
source "$(dirname "$0")/lib.sh"
I="$KFGI_BIN/kf-index"; S="$KFGI_BIN/kf-search"
[ -x /usr/sbin/sshd ] || { echo "SKIP: no /usr/sbin/sshd (openssh-server, scripts/install-deps.sh)"; exit 0; }
[ "$(id -u)" -eq 0 ] || { echo "SKIP: the test's sshd logins need root"; exit 0; }
tiny_config > tiny.yaml
sed -e "s|^target: tiny.yaml|target: $KFGI_TMP/tiny.yaml|" "$KFGI_SRC/test/tiny-target/search.yaml" > search.yaml
"$I" --config tiny.yaml --db base.sqlite 2>/dev/null
mkdir -p ssh /run/sshd
ssh-keygen -q -t ed25519 -N '' -f ssh/host
ssh-keygen -q -t ed25519 -N '' -f ssh/user
# The logins get a home of their own: the machine's own shell start-up files stay out of the test
# (a pyenv in root's .bashrc, say, that waits a minute for a lock when two logins start at once).
mkdir -p ssh/home
echo "environment=\"HOME=$KFGI_TMP/ssh/home\" $(cat ssh/user.pub)" > ssh/authorized
port=$(( 20000 + RANDOM % 20000 ))
start_sshd() {  # start_sshd N: an sshd on 127.0.0.N, the test's keys only
  cat > "ssh/sshd$1.conf" <<EOF
ListenAddress 127.0.0.$1:$port
HostKey $KFGI_TMP/ssh/host
AuthorizedKeysFile $KFGI_TMP/ssh/authorized
PermitUserEnvironment yes
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
UsePAM no
StrictModes no
PidFile $KFGI_TMP/ssh/sshd$1.pid
LogLevel INFO
EOF
  /usr/sbin/sshd -f "$KFGI_TMP/ssh/sshd$1.conf" -E "$KFGI_TMP/ssh/sshd$1.log"
}
below() { local p; for p in $(pgrep -P "$1" || true); do below "$p"; echo "$p"; done; }
stop_sshd() {  # stop_sshd N: the host is gone, with everything it ran
  [ -f "ssh/sshd$1.pid" ] || return 0
  local pid; pid=$(cat "ssh/sshd$1.pid")
  kill -9 $(below "$pid") "$pid" 2>/dev/null || true
  rm -f "ssh/sshd$1.pid"
}
trap 'stop_sshd 1; stop_sshd 2' EXIT
start_sshd 1 && start_sshd 2 || { echo "SKIP: sshd could not start: $(cat ssh/sshd*.log)"; exit 0; }
sshcmd="ssh -p $port -i $KFGI_TMP/ssh/user -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o BatchMode=yes -o LogLevel=ERROR"
for h in 1 2; do
  for _ in $(seq 50); do $sshcmd root@127.0.0.$h true 2>/dev/null && break; sleep 0.1; done
  $sshcmd root@127.0.0.$h true || fail "no login on 127.0.0.$h"
done
printf '1/%s root@127.0.0.1\n1/%s root@127.0.0.2\n' "$sshcmd" "$sshcmd" > logins
accepted() { grep -c "Accepted publickey" "ssh/sshd$1.log" || true; }
search() {  # search NAME [EXECUTOR ARGS]
  local name=$1; shift
  cp base.sqlite "$name.sqlite"
  "$S" --novelty --config search.yaml --db "$name.sqlite" --run "$name" --seed 5 --population 4 \
    --generations 3 "$@" 2> "$name.log"
}
same_as_local() {  # same_as_local NAME: the local run's front and individuals
  cmp -s local/pareto.csv "$1/pareto.csv" || fail "$1: Pareto front differs: $(diff local/pareto.csv "$1/pareto.csv")"
  [ "$(sqlite3 local.sqlite 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" = \
    "$(sqlite3 "$1.sqlite" 'SELECT group_concat(variant_hash) FROM individuals ORDER BY generation, slot')" ] \
    || fail "$1: individuals differ"
}
search local || fail "local executor: $(cat local.log)"
before1=$(accepted 1); before2=$(accepted 2)
search hosts --executor parallel --jobs 2 --sshloginfile logins || fail "two hosts: $(cat hosts.log)"
same_as_local hosts
n1=$(( $(accepted 1) - before1 )); n2=$(( $(accepted 2) - before2 ))
[ "$n1" -ge 1 ] && [ "$n2" -ge 1 ] || fail "evaluations not spread over both hosts: $n1 and $n2 logins"
echo "  two hosts: $n1 and $n2 evaluation jobs, the local front"

# Host 2 lost while the search runs: killed with its jobs once it has taken two.
before2=$(accepted 2)
search lost --executor parallel --jobs 2 --sshloginfile logins &
pid=$!
for _ in $(seq 600); do [ "$(( $(accepted 2) - before2 ))" -ge 2 ] && break; sleep 0.05; done
[ "$(( $(accepted 2) - before2 ))" -ge 2 ] || fail "host 2 took no job"
stop_sshd 2
wait $pid || fail "the search with a lost host: $(tail -5 lost.log)"
same_as_local lost
echo "  host 2 lost mid-run: the same front and individuals"
