// Server-Sent Events read from a fetch response body. EventSource cannot POST, and an
// experiment is started by POSTing its document, so the page reads the stream itself.
//
// # Behaviour
// Follows the HTML standard's event-stream parsing for the fields the service sends:
// `event:`, `data:` (several lines joined with "\n") and `id:`; comment lines (`: …`) and
// unknown fields are skipped; an event is dispatched at its blank line, so a stream cut
// mid-event yields nothing for that event. Lines end in LF, CR or CRLF, and may be split
// anywhere across chunks.

/** Yields `{event, data, id}` for each complete event of `body` (a ReadableStream of bytes). */
export async function* readEvents(body) {
  const reader = body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = '';
  let pending = emptyEvent();
  try {
    for (;;) {
      const { value, done } = await reader.read();
      if (done) return;
      buffer += value;
      let end;
      while ((end = lineEnd(buffer)) !== null) {
        const line = buffer.slice(0, end.at);
        buffer = buffer.slice(end.at + end.length);
        if (line === '') {
          if (pending.data.length) yield { event: pending.event || 'message', data: pending.data.join('\n'), id: pending.id };
          pending = emptyEvent();
        } else {
          addField(pending, line);
        }
      }
    }
  } finally {
    reader.releaseLock();
  }
}

function emptyEvent() {
  return { event: '', data: [], id: null };
}

/** Where the first complete line of `buffer` ends, or null while it may still grow. */
function lineEnd(buffer) {
  const at = buffer.search(/[\r\n]/);
  if (at < 0) return null;
  if (buffer[at] === '\n') return { at, length: 1 };
  // A CR at the chunk's end may be the first half of a CRLF.
  if (at + 1 === buffer.length) return null;
  return { at, length: buffer[at + 1] === '\n' ? 2 : 1 };
}

function addField(event, line) {
  if (line.startsWith(':')) return;
  const colon = line.indexOf(':');
  const name = colon < 0 ? line : line.slice(0, colon);
  let value = colon < 0 ? '' : line.slice(colon + 1);
  if (value.startsWith(' ')) value = value.slice(1);
  if (name === 'event') event.event = value;
  else if (name === 'data') event.data.push(value);
  else if (name === 'id') event.id = value;
}
