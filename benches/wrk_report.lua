-- wrk script for `cargo bench --bench service`: POSTs the JSON body given after `--` (or
-- sends wrk's plain GET when none is given) and prints the run as one JSON line: requests,
-- seconds, answers outside 2xx/3xx, socket errors and latency percentiles in microseconds.
-- No per-response callback, so the load generator does not read bodies into Lua.
--   wrk -t1 -c1 -d2s -s wrk_report.lua http://127.0.0.1:8080/v1/plan -- '{"map":"map1",...}'

function init(args)
    if args[1] then
        wrk.method = "POST"
        wrk.headers["Content-Type"] = "application/json"
        wrk.body = args[1]
    end
end

function done(summary, latency, _)
    local e = summary.errors
    io.write(string.format(
        '{"requests":%d,"seconds":%.6f,"not_ok":%d,"socket_errors":%d,' ..
        '"p50_us":%d,"p90_us":%d,"p99_us":%d}\n',
        summary.requests, summary.duration / 1e6, e.status,
        e.connect + e.read + e.write + e.timeout,
        latency:percentile(50), latency:percentile(90), latency:percentile(99)))
end
