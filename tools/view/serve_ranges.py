#!/usr/bin/env python3
"""Serves a folder over HTTP on 127.0.0.1 with byte ranges (Range: bytes=a-b).

Lichtblick's remote-file source reads an MCAP file by ranges; Python's http.server answers a
range request with the whole file, which it refuses. Used by lichtblick_check.sh.

    python3 serve_ranges.py FOLDER PORT
"""
import http.server
import os
import re
import sys


class RangeHandler(http.server.SimpleHTTPRequestHandler):
    range_left = None

    def send_head(self):
        wanted = self.headers.get("Range")
        path = self.translate_path(self.path)
        m = re.match(r"bytes=(\d+)-(\d*)$", wanted or "")
        if not m or not os.path.isfile(path):
            return super().send_head()
        size = os.path.getsize(path)
        first = int(m.group(1))
        last = min(int(m.group(2)) if m.group(2) else size - 1, size - 1)
        if first > last:
            self.send_error(416, "range not satisfiable")
            return None
        f = open(path, "rb")
        f.seek(first)
        self.send_response(206)
        self.send_header("Content-Type", "application/octet-stream")
        self.send_header("Content-Range", f"bytes {first}-{last}/{size}")
        self.send_header("Content-Length", str(last - first + 1))
        self.end_headers()
        self.range_left = last - first + 1
        return f

    def copyfile(self, source, outputfile):
        if self.range_left is None:
            return super().copyfile(source, outputfile)
        while self.range_left > 0:
            chunk = source.read(min(65536, self.range_left))
            if not chunk:
                break
            outputfile.write(chunk)
            self.range_left -= len(chunk)
        return None

    def end_headers(self):
        self.send_header("Accept-Ranges", "bytes")
        super().end_headers()

    def log_message(self, *args):
        pass


class QuietServer(http.server.ThreadingHTTPServer):
    def handle_error(self, request, client_address):
        # a browser that cancels a request resets its connection: not an error worth a trace
        if not isinstance(sys.exc_info()[1], (ConnectionResetError, BrokenPipeError)):
            super().handle_error(request, client_address)


if __name__ == "__main__":
    os.chdir(sys.argv[1])
    QuietServer(("127.0.0.1", int(sys.argv[2])), RangeHandler).serve_forever()
