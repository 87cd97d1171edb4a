#include "openapi.hpp"

namespace connect2d::server {
namespace {

// Kept by hand next to the route table in server.cpp; a test checks that both list the same
// operations.
constexpr const char* document = R"json(
{
  "openapi": "3.0.3",
  "info": {
    "title": "connect2d",
    "description": "Closed boundaries through unorganised 2D points (the Connect2D algorithm). Every error is JSON: {\"error\": {\"code\", \"message\", \"details\"}}. Every path also answers OPTIONS (204 with Allow, and CORS preflight headers for allowed origins) and GET paths answer HEAD.",
    "license": {"name": "see the repository"}
  },
  "paths": {
    "/v1/reconstruct": {
      "post": {
        "operationId": "reconstruct",
        "summary": "Reconstruct the boundary through a point set",
        "security": [{"bearer": []}, {}],
        "parameters": [
          {"name": "format", "in": "query", "required": false,
           "description": "json (default) or geojson; without it, Accept: application/geo+json selects GeoJSON",
           "schema": {"type": "string", "enum": ["json", "geojson"]}},
          {"name": "Accept", "in": "header", "required": false, "schema": {"type": "string"},
           "description": "application/geo+json for a GeoJSON FeatureCollection"}
        ],
        "requestBody": {
          "required": true,
          "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ReconstructRequest"}}}
        },
        "responses": {
          "200": {
            "description": "The curves through the points",
            "content": {
              "application/json": {"schema": {"$ref": "#/components/schemas/Result"}},
              "application/geo+json": {"schema": {"$ref": "#/components/schemas/FeatureCollection"}}
            }
          },
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "405": {"$ref": "#/components/responses/MethodNotAllowed"},
          "411": {"$ref": "#/components/responses/LengthRequired"},
          "413": {"$ref": "#/components/responses/TooLarge"},
          "415": {"$ref": "#/components/responses/UnsupportedMediaType"},
          "422": {"$ref": "#/components/responses/Unprocessable"},
          "503": {"$ref": "#/components/responses/Unavailable"}
        }
      }
    },
    "/v1/reconstruct/image": {
      "post": {
        "operationId": "reconstructImage",
        "summary": "Reconstruct the silhouette of an image",
        "description": "The foreground is the opaque part when the image has a varying alpha channel, otherwise the Otsu class of the gray image that covers less of the border. Its outer and hole contours are sampled every `spacing` px and reconstructed (components mode by default). Coordinates are pixels, x right, y down. The declared size is checked from the file header before decoding.",
        "security": [{"bearer": []}, {}],
        "parameters": [
          {"name": "mode", "in": "query", "required": false, "schema": {"type": "string", "enum": ["components", "single"], "default": "components"}},
          {"name": "spacing", "in": "query", "required": false, "description": "px between samples; default max(2, larger side / 256)", "schema": {"type": "number", "minimum": 0.5}},
          {"name": "threshold", "in": "query", "required": false, "description": "fixed threshold on gray (or alpha) instead of Otsu", "schema": {"type": "integer", "minimum": 0, "maximum": 255}},
          {"name": "invert", "in": "query", "required": false, "description": "swap foreground and background", "schema": {"type": "boolean", "default": false}}
        ],
        "requestBody": {
          "required": true,
          "content": {
            "image/png": {"schema": {"type": "string", "format": "binary"}},
            "image/jpeg": {"schema": {"type": "string", "format": "binary"}},
            "image/bmp": {"schema": {"type": "string", "format": "binary"}},
            "image/tiff": {"schema": {"type": "string", "format": "binary"}},
            "image/webp": {"schema": {"type": "string", "format": "binary"}},
            "multipart/form-data": {
              "schema": {"type": "object", "required": ["image"], "properties": {"image": {"type": "string", "format": "binary"}}}
            }
          }
        },
        "responses": {
          "200": {"description": "The curves, the image size and the sampled points",
                  "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ImageResult"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "405": {"$ref": "#/components/responses/MethodNotAllowed"},
          "411": {"$ref": "#/components/responses/LengthRequired"},
          "413": {"$ref": "#/components/responses/TooLarge"},
          "415": {"$ref": "#/components/responses/UnsupportedMediaType"},
          "422": {"$ref": "#/components/responses/Unprocessable"},
          "503": {"$ref": "#/components/responses/Unavailable"}
        }
      }
    },
    "/healthz": {
      "get": {
        "operationId": "healthz", "summary": "Liveness: the process answers",
        "responses": {"200": {"description": "Alive", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Status"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    },
    "/readyz": {
      "get": {
        "operationId": "readyz", "summary": "Readiness: 503 while draining",
        "responses": {"200": {"description": "Ready", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Status"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"},
                      "503": {"$ref": "#/components/responses/Unavailable"}}
      }
    },
    "/metrics": {
      "get": {
        "operationId": "metrics", "summary": "Prometheus metrics (text format 0.0.4)",
        "responses": {"200": {"description": "Metrics", "content": {"text/plain": {"schema": {"type": "string"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    },
    "/openapi.json": {
      "get": {
        "operationId": "openapi", "summary": "This document",
        "security": [{"bearer": []}, {}],
        "responses": {"200": {"description": "OpenAPI 3.0 document", "content": {"application/json": {"schema": {"type": "object"}}}},
                      "401": {"$ref": "#/components/responses/Unauthorized"},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    }
  },
  "components": {
    "securitySchemes": {
      "bearer": {"type": "http", "scheme": "bearer",
                 "description": "Only when the server runs with --token; /healthz, /readyz and /metrics never need it"}
    },
    "schemas": {
      "Point": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "ReconstructRequest": {
        "type": "object",
        "description": "Either points, or x and y of equal length",
        "properties": {
          "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}},
          "x": {"type": "array", "items": {"type": "number"}},
          "y": {"type": "array", "items": {"type": "number"}},
          "options": {
            "type": "object", "additionalProperties": false,
            "properties": {
              "mode": {"type": "string", "enum": ["single", "components"], "default": "single"},
              "delaunay": {"type": "string", "enum": ["auto", "subdiv2d", "cgal"], "default": "auto"},
              "stages": {"type": "boolean", "default": false}
            }
          }
        }
      },
      "Curve": {"type": "object", "properties": {"closed": {"type": "boolean"}, "indices": {"type": "array", "items": {"type": "integer"}}}},
      "Result": {
        "type": "object",
        "properties": {
          "curves": {"type": "array", "items": {"$ref": "#/components/schemas/Curve"}},
          "uncovered": {"type": "array", "items": {"type": "integer"}},
          "duplicates": {"type": "array", "items": {"type": "array", "items": {"type": "integer"}}},
          "stats": {"type": "object"},
          "stages": {"type": "object", "description": "With options.stages"}
        }
      },
      "ImageResult": {
        "allOf": [
          {"$ref": "#/components/schemas/Result"},
          {"type": "object", "properties": {
            "image": {"type": "object", "properties": {"width": {"type": "integer"}, "height": {"type": "integer"}, "spacing": {"type": "number"}, "contours": {"type": "integer"}}},
            "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}}
          }}
        ]
      },
      "FeatureCollection": {"type": "object", "description": "RFC 7946 FeatureCollection, one Feature per curve"},
      "Status": {"type": "object", "properties": {"status": {"type": "string"}}},
      "Error": {
        "type": "object", "required": ["error"],
        "properties": {
          "error": {
            "type": "object", "required": ["code", "message", "details"],
            "properties": {
              "code": {"type": "string"},
              "message": {"type": "string"},
              "details": {"type": "object", "description": "e.g. field, line, column, index, limits"}
            }
          }
        }
      }
    },
    "responses": {
      "BadRequest": {"description": "Malformed JSON, wrong types (details name the field or index), bad parameters, undecodable image (parse_error, invalid_option, invalid_parameter, invalid_image, missing_field, bad_request)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unauthorized": {"description": "Missing or wrong bearer token (unauthorized)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "NotFound": {"description": "No such path (not_found)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "MethodNotAllowed": {"description": "Method not allowed; the Allow header lists the allowed ones (method_not_allowed)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "LengthRequired": {"description": "POST without Content-Length, or with Transfer-Encoding (length_required)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "TooLarge": {"description": "Body, point count or image too large (body_too_large, too_many_points, image_too_large)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "UnsupportedMediaType": {"description": "Unsupported Content-Type or any Content-Encoding but identity (unsupported_media_type, unsupported_encoding)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unprocessable": {"description": "Degenerate geometry (too_few_points, collinear, non_finite with details.index) or an engine failure (engine_unavailable, triangulation_failed)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unavailable": {"description": "Queue full or draining (queue_full, draining); Retry-After says when to retry", "headers": {"Retry-After": {"schema": {"type": "integer"}}}, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}
    }
  }
}
)json";

}  // namespace

nlohmann::json openapi_document(const Config& config, const char* version) {
  nlohmann::json doc = nlohmann::json::parse(document);
  doc["info"]["version"] = version;
  doc["servers"] = {{{"url", "http://" + config.host + ":" + std::to_string(config.port)}}};
  // 404 applies to any path; it is listed once per operation for generated clients.
  for (auto& [path, item] : doc["paths"].items()) {
    for (auto& [method, op] : item.items()) op["responses"]["404"] = {{"$ref", "#/components/responses/NotFound"}};
  }
  return doc;
}

}  // namespace connect2d::server
