# cli: the scenemark command — parse, call ops and format, show.
