-- wrk script for `cargo bench --bench service`: POSTs the JSON body given after `--`; or,
-- with `-- --bodies FILE`, the bodies of FILE (one JSON document a line) round-robin, each
-- request the next body; or sends wrk's plain GET when nothing is given. Prints the run as
-- one JSON line: requests, seconds, answers outside 2xx/3xx, socket errors and latency
-- percentiles in microseconds. No per-response callback, so the load generator does not
-- read bodies into Lua.
--   wrk -t1 -c1 -d2s -s wrk_report.lua http://127.0.0.1:8080/v1/plan -- '{"map":"map1",...}'
--   wrk -t1 -c16 -d2s -s wrk_report.lua http://127.0.0.1:8080/v1/plan -- --bodies seeded.jsonl

local json_headers = { ["Content-Type"] = "application/json" }

-- Every non-empty line of `path` as a ready POST request to the URL's path.
local function requests_from(path)
    local requests = {}
    for line in io.lines(path) do
        if line ~= "" then
            requests[#requests + 1] = wrk.format("POST", nil, json_headers, line)
        end
    end
    assert(#requests > 0, "no request bodies in " .. tostring(path))
    return requests
end

function init(args)
    if args[1] == "--bodies" then
        local requests = requests_from(args[2])
        local next_request = 0
        -- Defined only in this mode: without it wrk sends its one fixed request.
        request = function()
            next_request = next_request % #requests + 1
            return requests[next_request]
        end
    elseif args[1] then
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
