// The page's Server-Sent Events reader (web/src/sse.js), fed byte streams split in the
// awkward places a network splits them: inside a line, between CR and LF, inside a
// multi-byte character. Runs in Node.js (its ReadableStream is the browser's).

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { readEvents } from '../src/sse.js';

function streamOf(chunks) {
  const encoder = new TextEncoder();
  return new ReadableStream({
    start(controller) {
      for (const chunk of chunks) controller.enqueue(typeof chunk === 'string' ? encoder.encode(chunk) : chunk);
      controller.close();
    },
  });
}

async function collect(chunks) {
  const events = [];
  for await (const event of readEvents(streamOf(chunks))) events.push(event);
  return events;
}

test('events with names, ids and data are read whole', async () => {
  const events = await collect(['event: experiment\ndata: {"total": 2}\n\n',
    ': keep-alive\n\n', 'event: cell\nid: 0\ndata: {"index": 0}\n\nevent: end\ndata: {}\n\n']);
  assert.deepEqual(events, [
    { event: 'experiment', data: '{"total": 2}', id: null },
    { event: 'cell', data: '{"index": 0}', id: '0' },
    { event: 'end', data: '{}', id: null },
  ]);
});

test('lines split across chunks, CRLF split between chunks and CR alone all end lines', async () => {
  const events = await collect(['eve', 'nt: progr', 'ess\r', '\ndata: {"done"', ': 1}\r', '\r', 'data:x\r\rdata: y\r\n\r\n']);
  assert.deepEqual(events, [
    { event: 'progress', data: '{"done": 1}', id: null },
    { event: 'message', data: 'x', id: null },
    { event: 'message', data: 'y', id: null },
  ]);
});

test('a multi-byte character split between chunks is decoded once', async () => {
  const bytes = new TextEncoder().encode('data: {"name": "‖q − goal‖"}\n\n');
  const events = await collect([bytes.slice(0, 17), bytes.slice(17)]);
  assert.equal(events.length, 1);
  assert.equal(JSON.parse(events[0].data).name, '‖q − goal‖');
});

test('several data lines join with newlines; an event cut off by the end of the stream is dropped', async () => {
  const events = await collect(['data: a\ndata: b\n\nevent: cell\ndata: {"index": 1']);
  assert.deepEqual(events, [{ event: 'message', data: 'a\nb', id: null }]);
});
